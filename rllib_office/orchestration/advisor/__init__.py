"""The daily advisor (docs/deploy.md): a building's meter log in, tomorrow's points out, from
the very controller objects the protocol benchmarks, driven through the controller seam.

`state` is the state folder (the experiment, the accepted days, the controller's state, written
atomically); `advise` the day's routine (append the logged days, refit, advise); `serve` the same
advice over HTTP, a Ray Serve app.
"""
