# Snakemake reads this profile by itself (the workflow's default profile).
# A console that shows which job runs, for which cases, without the noise:
quiet: [host, reason]
printshellcmds: false
# `run:` rules (copying case files, gathering sweep batches) run in a thread of the
# Snakemake process; without this Snakemake 9 spawns a whole Snakemake per such job.
force-use-threads: true
