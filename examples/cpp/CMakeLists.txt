# A program of its own built against an installed pistonopt (docs/user-guide.md,
# "Install and link"):
#
#   cmake --install build --prefix $HOME/pistonopt
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=$HOME/pistonopt
#   cmake --build build-example
#   build-example/friction_power configs/base.toml
cmake_minimum_required(VERSION 3.25)
project(friction_power LANGUAGES CXX)

# pistonopt::model (the simulator), pistonopt::optim (the design layer) and
# pistonopt::app (config files); each brings the one below it.
find_package(pistonopt 0.1 REQUIRED)

add_executable(friction_power friction_power.cc)
target_link_libraries(friction_power PRIVATE pistonopt::app)
