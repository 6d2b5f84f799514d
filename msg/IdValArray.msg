# Values per agent from one sender (B.3.1 idval array).
string id
IdVal[] data
