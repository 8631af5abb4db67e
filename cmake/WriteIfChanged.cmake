# abslam_write_if_changed(PATH CONTENT): writes CONTENT to PATH unless PATH holds it already,
# so the generated headers' users rebuild only when a value changes.
function(abslam_write_if_changed path content)
  set(old "")
  if(EXISTS "${path}")
    file(READ "${path}" old)
  endif()
  if(NOT old STREQUAL content)
    file(WRITE "${path}" "${content}")
  endif()
endfunction()
