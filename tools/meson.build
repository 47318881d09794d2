# Command-line tools. Each lives in a folder of its own.
subdir('marschner-eval')
subdir('marschner-bench')
