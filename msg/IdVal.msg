# A value for one agent id (B.3.1 idval).
string id
float32 value
