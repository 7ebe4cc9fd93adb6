"""The screwzmp web app: REST API, lesson pages and per-page meshcat scenes (FastAPI).

The application object is :data:`app.main.app`. Routes live one area per module in
``app/routes/``; every module there that defines ``router`` is mounted by :mod:`app.main`.
"""
