# brickvox-viewer: the sample animation viewer (GLFW window or headless PNG frames).
find_package(glfw3 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# The viewer's shaders include the library's public GLSL (shaders/) and its own viewer_layout.h.
set(viewer_spv_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${viewer_spv_dir})
set(viewer_spv "")
function(viewer_shader name source)
  set(out ${viewer_spv_dir}/${name}_spv.h)
  set(defs "")
  foreach(d ${ARGN})
    list(APPEND defs -D${d})
  endforeach()
  add_custom_command(OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -V ${defs} -I${PROJECT_SOURCE_DIR}/shaders -I${CMAKE_CURRENT_SOURCE_DIR}/shaders
            --quiet --depfile ${out}.d --vn ${name}_spv -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${source}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${source}
    DEPFILE ${out}.d
    COMMENT "glslang ${name}"
    VERBATIM)
  set(viewer_spv ${viewer_spv} ${out} PARENT_SCOPE)
endfunction()
viewer_shader(gbuffer_vert gbuffer.vert)
viewer_shader(gbuffer_frag gbuffer.frag)
viewer_shader(rays_shadow rays.comp MODE=0)
viewer_shader(rays_ao rays.comp MODE=1)
viewer_shader(rays_reflect rays.comp MODE=2)
viewer_shader(rays_composite rays.comp MODE=3)

add_executable(brickvox_viewer main.cpp options.cpp controls.cpp gpu.cpp renderer.cpp window.cpp scene_source.cpp overlay.cpp
               image_io.cpp check.cpp report.cpp ${viewer_spv})
set_target_properties(brickvox_viewer PROPERTIES OUTPUT_NAME brickvox-viewer)
target_include_directories(brickvox_viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${viewer_spv_dir})
target_link_libraries(brickvox_viewer PRIVATE brickvox::brickvox glfw Vulkan::Vulkan PkgConfig::STB)
# -Wno-restrict: GCC 12 false positives on "literal" + std::string (GCC bug 105329).
target_compile_options(brickvox_viewer PRIVATE -Wall -Wextra -Wno-missing-field-initializers -Wno-restrict)
# The check regenerates the GPU's rays on the host: the same float operations, no contraction.
set_source_files_properties(check.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
install(TARGETS brickvox_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Next to the brickvox tool: ./build/tools/brickvox-viewer.
set_target_properties(brickvox_viewer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)

if(BRICKVOX_BUILD_TESTS)
  set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
  set(viewer $<TARGET_FILE:brickvox_viewer>)
  set(vout ${CMAKE_CURRENT_BINARY_DIR}/test-out)
  # Headless on the built-in animated scene and on CesiumMan, with the validation layer: frames not
  # blank, moving, and every frame's shadow and AO decisions >= 99% equal to the CPU tracer's.
  add_test(NAME Viewer.HeadlessBuiltinCheck
           COMMAND ${expect} 0 "check passed: 6 frames" ${viewer} --headless --frames 6 --size 320x180 --out ${vout}/builtin --check --vk-validation)
  add_test(NAME Viewer.HeadlessCesiumManCheck
           COMMAND ${expect} 0 "check passed: 6 frames" ${viewer} ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb --headless --frames 6
                   --size 320x180 --fps 10 --out ${vout}/cesium --check --vk-validation --json)
  # An automatic grid (on the GPU, no readback) gives the same frames as the CPU's.
  add_test(NAME Viewer.HeadlessAutoGridCheck
           COMMAND ${expect} 0 "check passed: 3 frames" ${viewer} ${BRICKVOX_ASSETS}/gltf/CesiumMan/CesiumMan.glb --headless --frames 3
                   --size 160x90 --resolution auto --out ${vout}/auto --check --vk-validation)
  # The check can fail: a scene that does not move (speed 0) is caught.
  add_test(NAME Viewer.CheckCatchesStillScene
           COMMAND ${expect} 1 "nothing moves" ${viewer} --headless --frames 3 --size 160x90 --speed 0 --out ${vout}/still --check)
  # ... and a check that compares nothing fails too: one frame has none before it to show motion.
  add_test(NAME Viewer.CheckNeedsTwoFrames
           COMMAND ${expect} 1 "check FAILED: no frame had one before it to compare with" ${viewer} --headless --frames 1 --size 64x36 --out ${vout}/one --check)
  # Links inside --out DIR at the names of its frames are replaced, not written through.
  add_test(NAME Viewer.OutDirLinksNotFollowed COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_links_test.sh ${viewer} ${vout}/links)
  set_tests_properties(Viewer.OutDirLinksNotFollowed PROPERTIES PASS_REGULAR_EXPRESSION "ok: links in --out DIR not followed")
  # The windowed viewer under Xvfb, and a screenshot of the display.
  add_test(NAME Viewer.WindowedXvfb COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/xvfb_test.sh ${viewer} ${vout}/xvfb)
  # Bad input: exit 2 and a message naming the problem.
  add_test(NAME Viewer.Help COMMAND ${expect} 0 "usage: brickvox-viewer" ${viewer} --help)
  add_test(NAME Viewer.MissingFile COMMAND ${expect} 2 "no-such-file.glb" ${viewer} no-such-file.glb --headless --frames 1 --out ${vout}/bad)
  add_test(NAME Viewer.UnknownAnimation COMMAND ${expect} 2 "no animation 'dance'.*walk, wave" ${viewer} --animation dance --headless --frames 1 --out ${vout}/bad)
  add_test(NAME Viewer.BadOption COMMAND ${expect} 2 "--size: expected WxH" ${viewer} --size 10x --headless --frames 1 --out ${vout}/bad)
  add_test(NAME Viewer.SizeOverLimit COMMAND ${expect} 2 "--size: expected WxH with 16..8192" ${viewer} --size 9000x100 --headless --frames 1 --out ${vout}/bad)
  add_test(NAME Viewer.HeadlessNeedsFrames COMMAND ${expect} 2 "--headless needs --frames" ${viewer} --headless --out ${vout}/bad)
  # Models by reference and without substance: a buffer that is a FIFO, a directory or 2 GB; no mesh; no animation.
  add_test(NAME Viewer.BadModels COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bad_models_test.sh ${viewer} ${vout}/bad-models)
  set_tests_properties(Viewer.BadModels PROPERTIES PASS_REGULAR_EXPRESSION "all bad models handled" TIMEOUT 300)
  add_test(NAME Viewer.NoDisplay COMMAND env -u DISPLAY -u WAYLAND_DISPLAY ${expect} 2 "--headless" ${viewer} --frames 1)
  set_tests_properties(Viewer.HeadlessBuiltinCheck Viewer.HeadlessCesiumManCheck Viewer.WindowedXvfb PROPERTIES TIMEOUT 600)
  set_tests_properties(Viewer.WindowedXvfb PROPERTIES COST 70)  # a long test: started first by ctest -jN
endif()
