"""`showme plot`: the paper's figures as files, drawn by matplotlib (`figures.py`) from a
stored session or from in-process sessions, for `showme plot`
(`clients/cli/plot_commands.py`)."""
