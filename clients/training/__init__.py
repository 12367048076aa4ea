"""Policy training: the dialog as a Gymnasium environment (`dialog_env.py`) and the
search that learns the `learned` policy's numbers in it (`train_policy.py`)."""
