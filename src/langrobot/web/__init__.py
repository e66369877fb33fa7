"""The operator's views: the web dashboard (``langrobot serve``) and run recordings.

The dashboard talks to the cell only through Redis (``langrobot.bus``); see
docs/dashboard.md.
"""
