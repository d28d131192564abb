// Lab relief_mapping, displacement: the corners of the patches, passed on.
layout(location = 0) in vec3 a_position;
out vec3 c_position;
void main() { c_position = a_position; }
