// catenoid.cmd: Evolver's own cat.fe (a soap film between two coaxial rings, no bodies) set
// to rings of radius cosh(0.8) at z = -0.8 and 0.8 — a stable catenoid, r = cosh z — and
// relaxed; it made catenoid.dmp (Surface Evolver 2.70):
//   evolver-nox-d -x -f catenoid.cmd cat.fe
// The exact catenoid's area is 2 pi (zmax + sinh(2 zmax)/2) = 12.4896 for zmax = 0.8.
zmax := 0.8; rmax := cosh(zmax); recalc
r; u; g 20; r; u; V; g 50
r; u; V; g 100; U; g 100; u; V; g 100
dump "catenoid.dmp"
printf "@@ total_area %.17g\n", total_area
printf "@@ total_energy %.17g\n", total_energy
printf "@@ scale %.17g\n", scale
printf "@@ counts %d %d %d %d\n", vertex_count, edge_count, facet_count, body_count
foreach body bb do printf "@@ body %d %.17g %.17g %.17g\n", bb.id, bb.volume, bb.target, bb.pressure
q
