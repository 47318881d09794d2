# Fuzz targets. Each target is one C file defining LLVMFuzzerTestOneInput, with a
# committed corpus in corpus/<name>/. Every build runs the corpus through the
# target as an ordinary test (replay_main.c supplies main); a clang build with
# libFuzzer also builds fuzz-<name>, the fuzzer itself, which
# scripts/run-hardening.sh runs for a bounded time.
#
# To add a target: put targets/<name>.c (or .cpp) and corpus/<name>/ beside
# these, and add an entry to fuzz_targets with the dependencies it links (see
# README.md). run-hardening.sh fuzzes every target listed here.
fuzz_targets = {
  'params' : {'sources' : files('targets/params.c'), 'dependencies' : [marschner_dep, m_dep]},
  'eval-angles' : {'sources' : files('targets/eval_angles.c'),
                   'dependencies' : [marschner_dep, m_dep]},
  'eval-dirs' : {'sources' : files('targets/eval_dirs.c'),
                 'dependencies' : [marschner_dep, m_dep]},
  'check-batch' : {'sources' : files('targets/check_batch.c'),
                   'dependencies' : [marschner_dep, m_dep]},
  'eval-gradient' : {'sources' : files('targets/eval_gradient.c'),
                     'dependencies' : [marschner_dep, m_dep]},
  'plan' : {'sources' : files('targets/plan.c'), 'dependencies' : [marschner_dep, m_dep]},
  'sample' : {'sources' : files('targets/sample.c'), 'dependencies' : [marschner_dep, m_dep]},
  'table-eval' : {'sources' : files('targets/table_eval.c'),
                  'dependencies' : [marschner_dep, m_dep]},
}
# The table readers of tools/tables, when the tools are built.
if is_variable('tables_dep')
  fuzz_targets += {
    'table-csv' : {'sources' : files('targets/table_csv.cpp'), 'dependencies' : [tables_dep]},
  }
  if openexr_dep.found()
    fuzz_targets += {
      'table-exr' : {'sources' : files('targets/table_exr.cpp'), 'dependencies' : [tables_dep]},
    }
  endif
endif

fuzz_with_libfuzzer = false
if not get_option('fuzzing').disabled()
  fuzz_with_libfuzzer = cc.get_id() == 'clang' and cc.links('''
      #include <stddef.h>
      #include <stdint.h>
      int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }''',
    args : ['-fsanitize=fuzzer'], name : 'libFuzzer')
  if get_option('fuzzing').enabled() and not fuzz_with_libfuzzer
    error('-Dfuzzing=enabled needs clang with libFuzzer (Debian: clang, libclang-rt-14-dev)')
  endif
endif

fuzz_corpus_dir = meson.current_source_dir() / 'corpus'
foreach name, target : fuzz_targets
  rerun = 'fuzz-corpus-' + name in isa_rerun_tests
  replay = executable('fuzz-replay-' + name, target['sources'], 'replay_main.c',
    dependencies : target['dependencies'],
    link_whole : rerun ? [isa_guard] : [],
    override_options : ['cpp_std=c++17'])
  # The gradient's corpus makes elliptical models, each with its traced power tables
  # (about 0.1 s a model, ten a gradient call): 20 s on one core.
  test('fuzz-corpus-' + name, replay, args : [fuzz_corpus_dir / name],
    suite : rerun ? ['fuzz', 'isa'] : 'fuzz', timeout : 180,
    priority : test_priority.get('fuzz-corpus-' + name, 0))
  if rerun
    foreach isa : isa_names
      test('fuzz-corpus-' + name + '@' + isa, replay, args : [fuzz_corpus_dir / name],
        env : {'MARSCHNER_ISA' : isa}, suite : ['isa', 'isa-' + isa, 'isa-rerun'],
        timeout : 180, priority : test_priority.get('fuzz-corpus-' + name, 0))
    endforeach
  endif
  if fuzz_with_libfuzzer
    executable('fuzz-' + name, target['sources'],
      dependencies : target['dependencies'],
      c_args : ['-fsanitize=fuzzer'],
      cpp_args : ['-fsanitize=fuzzer'],
      link_args : ['-fsanitize=fuzzer'],
      override_options : ['cpp_std=c++17'])
  endif
endforeach
