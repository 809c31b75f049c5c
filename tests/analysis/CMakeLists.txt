# One folder per library of analysis/, as the code is laid out.
foreach(dir safety bounds simulation falsification tuning certification)
  add_subdirectory(${dir})
endforeach()
