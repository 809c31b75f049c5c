# The certification evidence: verdict rule, JSON, JUnit and HTML.
apverify_test(evidence_test SOURCES evidence_test.cc LIBS apverify_reports)
# The counterexample reader against hostile files (issue 15).
apverify_test(counterexample_io_test SOURCES counterexample_io_test.cc LIBS apverify_reports)
