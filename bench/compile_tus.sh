# bench/compile_tus.sh — sourced by compile_time.sh and compile_instructions.sh: writes the four
# TUs they compile into the folder $1 (eigen, umbrella, dem, user; see compile_time.sh).
write_compile_tus() {
  printf '#include <Eigen/Dense>\nint main() {}\n' > "$1/eigen.cpp"
  printf '#include <rheodem/rheodem.hpp>\nint main() {}\n' > "$1/umbrella.cpp"
  printf '#include <rheodem/dem.hpp>\nint main() {}\n' > "$1/dem.cpp"
  cp bench/compile_time_user.cpp "$1/user.cpp"
}
