# The sender's list of latest known state timestamps (B.1.1 idstamparray).
string sender
time stamp
IdStamp[] data
