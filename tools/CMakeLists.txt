add_executable(brickvox_cli brickvox.cpp)
