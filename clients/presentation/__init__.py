"""What a person sees: coloured boards and transcripts in the terminal, pictures of the
learned tree, the report of one session."""
