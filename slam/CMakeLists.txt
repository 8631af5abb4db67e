# Order follows the dependency direction of DESIGN.md section 1.
foreach(m util geometry feature solve map match optimize place tracking mapping loop io eval system)
  add_subdirectory(${m})
endforeach()
