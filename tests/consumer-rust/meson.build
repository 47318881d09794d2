# A second language on the C ABI: Rust with hand-written extern "C" declarations,
# no crates, checked against the shared vectors.
rustc = find_program('rustc', required : get_option('consumer_rust'))
if rustc.found()
  test('consumer-rust', python3,
    args : [files('build_and_run.py'), rustc.full_path(), files('main.rs'), libmarschner,
            meson.current_build_dir(), '--', vector_files],
    suite : 'consumer',
    timeout : 300)
endif
