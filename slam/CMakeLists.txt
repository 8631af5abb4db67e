# Order follows the dependency direction of docs/architecture.md (lower modules first).
foreach(m util geometry feature solve map match optimize tracking mapping io eval system)
  add_subdirectory(${m})
endforeach()
