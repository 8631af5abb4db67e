# Order follows the dependency direction of docs/architecture.md (lower modules first).
foreach(m util geometry feature solve map match optimize place tracking mapping loop io eval system)
  add_subdirectory(${m})
endforeach()
