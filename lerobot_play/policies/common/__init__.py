"""Components shared by the play policies (Play-BC, LMP/GCBC).

- :mod:`.discretized_logistic`: the mixture-of-discretized-logistics action distribution and its head.
- :mod:`.recurrent`: a stacked LSTM/GRU with a fused window path and a single-step cell path.
- :mod:`.windows`: the RAM frame table and the random-length window gatherer (with last-real-step goals).
"""
