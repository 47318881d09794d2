# Importance sampling: goodness of fit, normalisation, bias, weights, consistency.
test_sample_chi2_exe = executable('test_sample_chi2', 'test_sample_chi2.c',
  dependencies : [marschner_dep, m_dep])
test('test_sample_chi2', test_sample_chi2_exe, suite : 'sampling', timeout : 600)
test_sample_exe = executable('test_sample', 'test_sample.c', dependencies : [marschner_dep, m_dep])
test('test_sample', test_sample_exe, suite : 'sampling', timeout : 600)
test_normal_exe = executable('test_normal', 'test_normal.c', dependencies : [marschner_internal_dep])
test('test_normal', test_normal_exe, suite : 'sampling')
test_sample_holes_exe = executable('test_sample_holes', 'test_sample_holes.c',
  dependencies : [marschner_dep, m_dep])
test('test_sample_holes', test_sample_holes_exe, suite : 'sampling', timeout : 300)
