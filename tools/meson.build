gemgen_exe = executable('gemgen', 'gemgen.c', include_directories : src_inc, dependencies : [common_dep], install : false)
