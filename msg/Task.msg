# A node of the weighted task tree (B.2.1 task); thesis spellings fixed.
string sender
uint32 id
time stamp
uint32 parent
uint32[] children
bool metatask
float32 weight
# Where a simple task is done; unused for meta-tasks.
geometry_msgs/Point position
