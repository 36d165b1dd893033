# Snakemake reads this profile by itself (the workflow's default profile):
# a console that shows which job runs, for which cases, without the noise.
quiet: [host, reason]
printshellcmds: false
