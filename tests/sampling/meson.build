# Importance sampling: goodness of fit, normalisation, bias, weights, consistency.
# All but test_normal (normal.h alone) run per ISA (isa_rerun_tests, tests/meson.build);
# test_sample_chi2 and test_sample have full forms.
foreach t : ['test_sample_chi2', 'test_sample']
  exe = executable(t, t + '.c', dependencies : [marschner_dep, m_dep], link_whole : isa_guard)
  test(t, exe, suite : ['sampling', 'isa'], timeout : 600, priority : test_priority[t])
  foreach isa : isa_names
    test(t + '@' + isa, exe, env : {'MARSCHNER_ISA' : isa}, timeout : 600,
      priority : test_priority[t],
      suite : ['isa', 'isa-' + isa, 'isa-rerun'])
  endforeach
  test(t + '-full', exe, args : ['--full'], suite : 'full', timeout : 900,
    priority : test_priority.get(t + '-full', test_priority[t]))
endforeach
test_normal_exe = executable('test_normal', 'test_normal.c', dependencies : [marschner_internal_dep])
test('test_normal', test_normal_exe, suite : 'sampling')
test_sample_holes_exe = executable('test_sample_holes', 'test_sample_holes.c',
  dependencies : [marschner_dep, m_dep], link_whole : isa_guard)
test('test_sample_holes', test_sample_holes_exe, suite : ['sampling', 'isa'], timeout : 300)
foreach isa : isa_names
  test('test_sample_holes@' + isa, test_sample_holes_exe, env : {'MARSCHNER_ISA' : isa},
    timeout : 300, suite : ['isa', 'isa-' + isa, 'isa-rerun'])
endforeach
