// Splat mode: the cells an edit's resampling reads again. An edit changes the distance field
// everywhere, but the nodes it touched are at least as far as the box of their bounds (before and
// after), so a cell whose centre is more than 4 half diagonals from the box decides as before: its
// surface test, the Newton steps from its centre (within 2 half diagonals of it) and the gradients
// there all take the other nodes' distances, which are nearer. A cell's parent is dirty when it is
// (its centre is one child's half diagonal away, its bound twice the child's), so a clean cell's
// subtree is clean and the sampler stops there.
bool splatCellDirty(vec3 centre, float half_, vec3 boxMin, vec3 boxMax) {
  vec3 outside = max(max(boxMin - centre, centre - boxMax), vec3(0.0));
  return length(outside) <= 4.0 * 1.7320508 * half_;
}
