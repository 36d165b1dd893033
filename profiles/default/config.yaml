# Snakemake reads this profile by itself (the workflow's default profile); a workflow that uses
# coatgear as a module passes it with --workflow-profile <coatgear>/profiles/default.
# A console that shows which job runs, for which cases, without the noise (no rule runs a
# shell command, so printing shell commands would print "Shell command: None" per job):
quiet: [host, reason]
printshellcmds: false
# `run:` rules (copying case files, gathering sweep batches) run in a thread of the
# Snakemake process; without this Snakemake 9 spawns a whole Snakemake per such job.
force-use-threads: true
# Every rule declares its own threads and resources (workflow/rules/*.smk). No
# default-resources here: a workflow profile's default-resources would replace a cluster
# profile's (its partition and account) instead of adding to them.
# The greedy scheduler: the ILP scheduler starts its solver (cbc) at every scheduling round, about
# 30 times in a cold `all`, for no shorter run on two cores.
scheduler: greedy
