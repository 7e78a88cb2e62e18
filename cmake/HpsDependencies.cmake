# Every dependency comes from a Debian package (scripts/install_deps.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.71 REQUIRED) # Boost.Graph and Boost.Heap are header-only
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search io features filters segmentation
             visualization) # visualization: hps_viewer
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
