# cmake -P checks of a render's display (PNG) against its EXR and the OCIO config written beside it.
#   -DPLATEAU=<plateau> -DOIIOTOOL=<oiiotool> -DIDIFF=<idiff> -DIINFO=<iinfo> -DWORKDIR=<dir> -DCHECK=<what>
#   -DARGS=<@@-separated plateau render arguments>
# CHECK=roundtrip: `oiiotool --colorconfig NAME.ocio NAME.exr --ociodisplay sRGB VIEW` must give
#   the PNG within 1/255 on every pixel (the exposure and the gamut compression are in the config).
# CHECK=exposure:  every PNG in WORKDIR carries the same plateau:exposure_stops, equal to EXPECT.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
string(REPLACE "@@" ";" ARGS "${ARGS}")
execute_process(COMMAND ${PLATEAU} render ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                WORKING_DIRECTORY "${WORKDIR}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plateau render failed (${rc}): ${out}${err}")
endif()
message(STATUS "${out}")
if(CHECK STREQUAL "roundtrip")
  execute_process(COMMAND ${OIIOTOOL} --colorconfig ${WORKDIR}/${NAME}.ocio ${WORKDIR}/${NAME}.exr
                  --ociodisplay sRGB "${VIEW}" --ch R,G,B -d uint8 -o ${WORKDIR}/oiiotool.png
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o2 ERROR_VARIABLE e2)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "oiiotool failed (${rc}): ${o2}${e2}")
  endif()
  # 1/255 = 0.00392: a difference of one code value at most, on no more than 0 % of the pixels above it.
  execute_process(COMMAND ${IDIFF} -fail 0.00393 -failpercent 0 -warn 0.00393 ${WORKDIR}/${NAME}.png
                  ${WORKDIR}/oiiotool.png RESULT_VARIABLE rc OUTPUT_VARIABLE o3 ERROR_VARIABLE e3)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the PNG and oiiotool's display of the EXR differ by more than 1/255:\n${o3}${e3}")
  endif()
  message(STATUS "${o3}")
elseif(CHECK STREQUAL "exposure")
  file(GLOB pngs "${WORKDIR}/*.png")
  list(LENGTH pngs n)
  if(n LESS 1)
    message(FATAL_ERROR "no PNG written")
  endif()
  foreach(png IN LISTS pngs)
    execute_process(COMMAND ${IINFO} -v ${png} OUTPUT_VARIABLE info)
    if(NOT info MATCHES "plateau:exposure_stops: \"([^\"]*)\"")
      message(FATAL_ERROR "${png}: no plateau:exposure_stops")
    endif()
    set(e "${CMAKE_MATCH_1}")
    if(DEFINED EXPECT AND NOT e STREQUAL "${EXPECT}")
      message(FATAL_ERROR "${png}: exposure ${e}, expected ${EXPECT}")
    endif()
    if(DEFINED first AND NOT e STREQUAL "${first}")
      message(FATAL_ERROR "${png}: exposure ${e} differs from the first frame's ${first}")
    endif()
    set(first "${e}")
  endforeach()
  message(STATUS "${n} PNG(s), exposure ${first}")
else()
  message(FATAL_ERROR "unknown CHECK '${CHECK}'")
endif()
