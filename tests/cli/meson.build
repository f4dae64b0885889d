# The built program on files and options (exit codes, one-line errors, JSON output).
python3 = find_program('python3')
test('cli_contract', python3,
  args : [files('test_contract.py'), caustics_exe, test_data_dir],
  suite : 'cli', timeout : 600)
test('progress', python3,
  args : [files('test_progress.py'), caustics_exe],
  suite : 'cli')
test('models_current', python3,
  args : [files('test_models_current.py'), gemgen_exe, models_dir],
  suite : 'cli')
