# One agent's state timestamp, as known by the sender (B.1.1 idstamp).
string id
time stamp
