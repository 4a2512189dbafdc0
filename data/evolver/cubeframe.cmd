// cubeframe.cmd: the relaxation of cubeframe.fe that made cubeframe.dmp (Surface Evolver 2.70):
//   evolver-nox-d -x -f cubeframe.cmd cubeframe.fe
// Iterate, refine three times with equiangulation (u) and vertex averaging (V) between the
// steps, conjugate gradients (U toggles them), tiny edges removed (t).
g 10; r; g 20; u; V; g 20
r; u; V; g 50; U
r; u; V; g 50; t 0.02; u; V; g 50
U; g 100; u; V; g 100
dump "cubeframe.dmp"
printf "@@ total_area %.17g\n", total_area
printf "@@ total_energy %.17g\n", total_energy
printf "@@ scale %.17g\n", scale
printf "@@ counts %d %d %d %d\n", vertex_count, edge_count, facet_count, body_count
foreach body bb do printf "@@ body %d %.17g %.17g %.17g\n", bb.id, bb.volume, bb.target, bb.pressure
q
