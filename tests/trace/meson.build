# Tests of the beam tracer: physics oracles (slab series, prism deviation, Beer–Lambert),
# energy balance and batch invariants.
trace_fixtures = files('fixtures.c')
foreach t : ['slab', 'prism', 'geom', 'energy']
  exe = executable('test_trace_' + t, 'test_trace_' + t + '.c', trace_fixtures,
    include_directories : test_inc,
    dependencies : [trace_dep])
  test('trace_' + t, exe, suite : 'unit', args : t == 'energy' ? [models_dir] : [],
    timeout : 120)
endforeach

# The command line: caustics trace on the models in models/.
python3 = find_program('python3')
test('cli_trace', python3, args : [files('cli_trace.py'), caustics_exe, models_dir],
  suite : 'cli', timeout : 300)
