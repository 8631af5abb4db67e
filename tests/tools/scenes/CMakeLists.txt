# make_scenes writes the committed scenes/ byte for byte (town, campus and street), when built by
# the compiler that wrote them (the project's Release build, GCC): another compiler rounds the
# textures' floating point differently. So the test is in the `scenario` label, which runs on the
# Release build, and not in `unit`, which also runs on CI's clang sanitizer build.
add_test(NAME make_scenes_committed
  COMMAND bash -c "rm -rf \"$1\" && mkdir -p \"$1\" && \"$2\" \"$1\" && diff -r \"$1\" \"$3\""
          _ ${CMAKE_CURRENT_BINARY_DIR}/scenes $<TARGET_FILE:make_scenes> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(make_scenes_committed PROPERTIES LABELS scenario TIMEOUT 120)
