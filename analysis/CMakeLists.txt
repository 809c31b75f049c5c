# One library per concern; each links only what it uses:
#   safety <- simulation <- falsification <- tuning, certification
foreach(dir safety simulation falsification tuning certification)
  add_subdirectory(${dir})
endforeach()
