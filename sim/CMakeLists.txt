foreach(m scenario road physics render sensors writer)
  add_subdirectory(${m})
endforeach()
