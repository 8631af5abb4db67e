# Order follows the dependency direction of DESIGN.md section 1.
foreach(m util geometry feature solve map match optimize tracking mapping io eval system)
  add_subdirectory(${m})
endforeach()
