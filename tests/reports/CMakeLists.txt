# The certification evidence: verdict rule, JSON, JUnit and HTML.
apverify_test(evidence_test SOURCES evidence_test.cc LIBS apverify_reports)
# The tune report's reach projection and report.html on hand-made data.
apverify_test(tune_html_test SOURCES tune_html_test.cc LIBS apverify_reports)
target_compile_definitions(tune_html_test PRIVATE
  APVERIFY_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/analysis/scenarios")

# The counterexample reader against hostile files (issue 15).
apverify_test(counterexample_io_test SOURCES counterexample_io_test.cc LIBS apverify_reports)

# The campaign journal: exact records, a torn last line, located errors.
apverify_test(campaign_journal_test SOURCES campaign_journal_test.cc LIBS apverify_reports)

# The certification journal: exact parts, located errors, the header compared.
apverify_test(certify_journal_test SOURCES certify_journal_test.cc LIBS apverify_reports)

# The tuning journal: exact stages (the falsifier's result, a trade-off point).
apverify_test(tune_journal_test SOURCES tune_journal_test.cc LIBS apverify_reports)
