# One library per folder, lower modules first (the layering: tools/check-includes.sh).
foreach(m geometry scenario road physics render sensors writer generate shake)
  add_subdirectory(${m})
endforeach()
