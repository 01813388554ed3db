find_package(Vulkan REQUIRED)
target_sources(brickvox PRIVATE ${CMAKE_CURRENT_LIST_DIR}/context.cpp)
target_link_libraries(brickvox PUBLIC Vulkan::Vulkan)
