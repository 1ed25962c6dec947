# Local default profile: Snakemake picks it up by itself (through the `profiles` link at the
# repository root, next to the Snakefile). A command-line option overrides any line here.
cores: all                 # every core of this machine; `--cores 2` on the command line wins
rerun-incomplete: true     # a job cut off by Ctrl-C or a crash is redone, never taken as a result
printshellcmds: true
