# One library per concern; each links only what it uses:
#   safety, bounds <- simulation <- falsification <- tuning, certification
foreach(dir safety bounds simulation falsification tuning certification)
  add_subdirectory(${dir})
endforeach()
