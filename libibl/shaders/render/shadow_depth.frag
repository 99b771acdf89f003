#version 430 core
// The depth buffer is the whole result; polygon offset (set by the renderer) supplies the
// slope-scaled bias.

void main() {}
