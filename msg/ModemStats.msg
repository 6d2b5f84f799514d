# Modem channel statistics from globalsync (model: modem), one entry per directed link.
time stamp
string mac          # tdma | aloha
string rate         # the channel file's rate: a rate number or auto
ModemLinkStats[] links
