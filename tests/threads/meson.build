# One model shared by many threads gives one thread's results, bit for bit; the
# hardening script also runs this under ThreadSanitizer.
shared_model_exe = executable('shared-model', 'shared_model.c',
  dependencies : [marschner_dep, m_dep, dependency('threads')])
test('threads-shared-model', shared_model_exe, args : ['8', '24'], suite : 'threads')
