# The model against the traced fiber (docs/model.md, "Accuracy against the
# traced fiber"): needs the tracer, so the tools and C++17.
test_accuracy_exe = executable('test-accuracy', 'test_accuracy.cpp', 'compare.cpp',
  dependencies : [marschner_dep, trace_dep],
  override_options : ['cpp_std=c++17'])
foreach t : ['circular', 'elliptical']
  test('accuracy-' + t, test_accuracy_exe, args : [t], suite : 'accuracy', timeout : 240,
    is_parallel : false, priority : alone_priority)
endforeach
