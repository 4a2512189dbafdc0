// cluster5.cmd: the relaxation of cluster5.fe that made cluster5.dmp (Surface Evolver 2.70):
//   evolver-nox-d -x -f cluster5.cmd cluster5.fe
// Iterate, refine three times with equiangulation (u) and vertex averaging (V) between the
// steps, conjugate gradients (U toggles them) for the slow modes, tiny edges removed (t) where
// refinement crowded the four-fold vertices, and the Plateau borders refined once more.
g 10; r; g 20; u; V; g 20
r; u; V; U; g 50; u; V; g 50; U
r; u; V; g 50; t 0.02; u; V; g 50; t 0.02; u; V; g 50
U; g 100; t 0.02; u; V; g 100
refine edge where valence == 3; u; V; g 50; u; V; g 100
dump "cluster5.dmp"
printf "@@ total_area %.17g\n", total_area
printf "@@ total_energy %.17g\n", total_energy
printf "@@ scale %.17g\n", scale
printf "@@ counts %d %d %d %d\n", vertex_count, edge_count, facet_count, body_count
foreach body bb do printf "@@ body %d %.17g %.17g %.17g\n", bb.id, bb.volume, bb.target, bb.pressure
q
