# Compiler flags shared by every cliffhop target. Never -march=native: Debian's FCL is built
# without it and Eigen's alignment would then differ between our code and the library.
add_library(cliffhop_build_flags INTERFACE)
add_library(cliffhop::build_flags ALIAS cliffhop_build_flags)
target_compile_options(cliffhop_build_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference>
  # GCC 12 warns falsely about std::string concatenation (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${CLIFFHOP_WARNINGS_AS_ERRORS}>:-Werror>)
if(CLIFFHOP_SANITIZE)
  target_compile_options(cliffhop_build_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(cliffhop_build_flags INTERFACE -fsanitize=address,undefined)
endif()
