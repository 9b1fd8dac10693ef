# an empty file (comments only)
