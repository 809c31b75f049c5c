# Benchmarks of the M545 model: the d* query in both tiers and the model part
# of a control tick.
if(TARGET apverify_model)
  apverify_bench(model_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/model_bench.cc LIBS apverify_model)
endif()
