// A seven-bubble room for POV-Ray 3.7 — the peer scene of bench/run.sh, built to ask POV-Ray
// for work comparable to `plateau render --preset hypercube`: the same camera, a room of the
// same size (12 x 8 x 12, centre (0, 1, 0)) whose walls carry the same five bright windows and
// a 3 x 3 grid of ceiling lights, and seven bubbles arranged like the hypercube's cluster (one
// small bubble in the middle, six around it on the axes). Every surface of the room emits its
// colour (no light sources, no shadow rays), as Plateau's room does; the bubbles are clear,
// reflective spheres of index 1 (a film does not bend light) with POV-Ray's thin-film
// interference ("irid"), so every camera ray reflects off and passes through every film it
// meets. One ray per pixel (no anti-aliasing), as Plateau's preset.
#version 3.7;

global_settings {
    assumed_gamma 1.0
    max_trace_level 24      // rays cross up to ~14 films
    adc_bailout 1 / 255     // stop rays that can no longer change a pixel
}

camera {
    perspective
    location <2.6, 1.3, 3.2>
    look_at <0, -0.05, 0>
    sky <0, 1, 0>
    right -x * image_width / image_height   // POV-Ray is left-handed: mirror x to match
    angle 60.0                              // horizontal; 36 deg vertical at 16:9
}

#declare Glow = function(r) { r }
#macro Emitter(C, E)
    texture { pigment { rgb C } finish { ambient 0 diffuse 0 emission E } }
#end

// The room: walls (warm off-white), floor (wood), ceiling (white).
box { <-6, -3, -6>, <6, 5, 6> inverse
    texture { pigment { rgb <0.80, 0.74, 0.66> } finish { ambient 0 diffuse 0 emission 0.09 } } }
plane { y, -2.999 Emitter(<0.45, 0.25, 0.12>, 0.10) }
plane { -y, -4.999 Emitter(<0.85, 0.85, 0.85>, 0.14) }

// Windows (daylight) with dark bars, on the walls.
#macro Window(Centre, U, V, W, H, Nx, Ny)
    union {
        box { Centre - U * W / 2 - V * H / 2, Centre + U * W / 2 + V * H / 2 + <0.001, 0.001, 0.001>
            Emitter(<1, 1, 1>, 6) }
        #local i = 1;
        #while (i < Nx)
            box { Centre + U * (-W / 2 + i * W / Nx - 0.05) - V * H / 2 - <0.002, 0, 0.002> * 0,
                  Centre + U * (-W / 2 + i * W / Nx + 0.05) + V * H / 2 + <0.003, 0.003, 0.003>
                Emitter(<0.03, 0.03, 0.03>, 1) }
            #local i = i + 1;
        #end
        #local j = 1;
        #while (j < Ny)
            box { Centre - U * W / 2 + V * (-H / 2 + j * H / Ny - 0.05),
                  Centre + U * W / 2 + V * (-H / 2 + j * H / Ny + 0.05) + <0.003, 0.003, 0.003>
                Emitter(<0.03, 0.03, 0.03>, 1) }
            #local j = j + 1;
        #end
    }
#end
Window(<-2.8, 1.8, -5.99>, x, y, 4.2, 5.0, 3, 4)
Window(< 2.8, 1.8, -5.99>, x, y, 4.2, 5.0, 3, 4)
Window(<-5.99, 1.6, 0.0>, z, y, 8.0, 4.4, 5, 3)
Window(< 5.99, 1.8, -1.0>, z, y, 5.0, 4.0, 3, 3)
Window(<0.0, 1.8, 5.99>, x, y, 6.0, 4.0, 4, 3)

// Ceiling lights (3 x 3, warm).
#local i = -1;
#while (i <= 1)
    #local k = -1;
    #while (k <= 1)
        box { <i * 4 - 0.9, 4.98, k * 4 - 0.9>, <i * 4 + 0.9, 4.999, k * 4 + 0.9> Emitter(<1.0, 0.72, 0.42>, 8) }
        #local k = k + 1;
    #end
    #local i = i + 1;
#end

// Seven bubbles: clear, reflective, thin-film interference; index 1 (films do not refract).
#declare Film = material {
    texture {
        pigment { rgbf <1, 1, 1, 1> }
        finish {
            ambient 0 diffuse 0
            reflection { 0.02, 0.6 fresnel on }
            irid { 0.6 thickness 0.45 turbulence 0.5 }
            conserve_energy
        }
    }
    interior { ior 1.0 }
}
#declare R = 0.55;
#declare D = 0.62;
sphere { <0, -0.05, 0>, 0.32 material { Film } }
sphere { < D, -0.05, 0>, R material { Film } }
sphere { <-D, -0.05, 0>, R material { Film } }
sphere { <0, -0.05 + D, 0>, R material { Film } }
sphere { <0, -0.05 - D, 0>, R material { Film } }
sphere { <0, -0.05, D>, R material { Film } }
sphere { <0, -0.05, -D>, R material { Film } }
