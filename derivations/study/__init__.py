"""Problem detection and correction (Sec. IV.B): competing implementations of a simulated loop
compared against the system they simulate, ranked, and corrected.

The stage after the responses: a study (:mod:`.file`) names a reference and candidates, or
variations of a configuration along axes (:mod:`.axes`), each a mechanical rewrite of its
program text or timing (:mod:`.variation`); every candidate is measured by the transition-matrix
route and the Sec. IV.A metrics (:mod:`.measure`), ranked (:mod:`.ranking`), run locally or on a
Dask cluster (:mod:`.sweep`), and an integration's advance ratio corrected (:mod:`.correction`).
"""
