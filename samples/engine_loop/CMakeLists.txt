add_executable(engine_loop main.cpp)
target_link_libraries(engine_loop PRIVATE brickvox::brickvox)
# Vulkan structs are value-initialized from their sType only ({VK_STRUCTURE_TYPE_...}), on purpose.
target_compile_options(engine_loop PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
if(BRICKVOX_BUILD_TESTS)
  # The integration example runs 100 frames of a 57k-triangle animated scene on the Vulkan backend.
  add_test(NAME Sample.EngineLoop100Frames COMMAND engine_loop --backend vulkan --frames 100 --instances 9 --resolution 128 --assets ${BRICKVOX_ASSETS})
  set_tests_properties(Sample.EngineLoop100Frames PROPERTIES TIMEOUT 900 PASS_REGULAR_EXPRESSION "100 frames, mean" COST 30)
  # The record path, counted from outside the process (../shared/tools/vkcount.c).
  add_test(NAME Sample.EngineLoopHostCalls
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vkcount_test.sh $<TARGET_FILE:engine_loop> ${BRICKVOX_ASSETS} ${BRICKVOX_ASSETS}/../tools/vkcount.c)
  set_tests_properties(Sample.EngineLoopHostCalls PROPERTIES SKIP_RETURN_CODE 77)
  # The frame's dependency chain: barriers and dispatches per frame, 9k and 1M triangles, grids 128 and 1024.
  add_test(NAME Sample.EngineLoopFrameChain
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vkcount_chain_test.sh $<TARGET_FILE:engine_loop> ${BRICKVOX_ASSETS} ${BRICKVOX_ASSETS}/../tools/vkcount.c)
  set_tests_properties(Sample.EngineLoopFrameChain PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500 COST 40)
  # Bad arguments: exit 2 and one line naming the option and its limits.
  add_test(NAME Sample.EngineLoopBadArguments COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_args_test.sh $<TARGET_FILE:engine_loop>)
  # Character models it cannot animate (no animation, no mesh, not skinned, a FIFO buffer): exit 2 and one line.
  add_test(NAME Sample.EngineLoopBadModels COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bad_models_test.sh $<TARGET_FILE:engine_loop>
           ${BRICKVOX_ASSETS} ${CMAKE_CURRENT_BINARY_DIR}/bad-models)
  set_tests_properties(Sample.EngineLoopBadModels PROPERTIES PASS_REGULAR_EXPRESSION "all bad character models refused" TIMEOUT 300)
endif()
