# The certification evidence: verdict rule, JSON, JUnit and HTML.
apverify_test(evidence_test SOURCES evidence_test.cc LIBS apverify_reports)
