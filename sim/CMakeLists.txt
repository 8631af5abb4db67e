foreach(m scenario road physics render sensors writer generate)
  add_subdirectory(${m})
endforeach()
