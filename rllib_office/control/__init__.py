"""What every controller shares, SAC or black-box: its day and evaluation tables, the files a
checkpoint carries them in, the result keys Tune sees, and the evaluation of its policy.

The controller seam: a controller deploys real days on the target office and learns from their
bills. `rllib_office.rl.sac.OfficeSAC` (an RLlib Algorithm) and
`rllib_office.blackbox.controller.BlackBoxController` both keep their days here, so the suite's
Tune trial, sweeps, report and exports read one layout. Pure numpy and pandas: no Ray.
"""
