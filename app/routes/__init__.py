"""One module per area of the app; each defines ``router`` (and optionally ``setup(app)``)."""
