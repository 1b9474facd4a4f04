"""Campaigns: a controller (or a design) judged over many dispersed cases, with confidence
bounds, and the worst case searched for on purpose.

    >>> from marsis_sim import campaign
    >>> spec = campaign.CampaignSpec.load("ros_ws/campaigns/paper_closed_loop.yaml")
    >>> campaign.run_campaign(spec, "campaigns/paper_closed_loop")
    >>> df = campaign.load("campaigns/paper_closed_loop")       # pandas, one row per case

A spec (:mod:`.spec`) names a base scenario, requirements, dispersions and a sampling; each
case (:mod:`.case`) is that scenario with its draws applied, run in process (:mod:`.inprocess`,
the default) or through ROS (:mod:`.ros_tier`), on an engine (:mod:`.engines`: local or
Dask), into Parquet files (:mod:`.store`) that resume. :mod:`.report` gives the statistics,
:mod:`.rerun` replays a case as a ROS run, :mod:`.worst` searches the worst case.
"""
__all__ = ["CampaignSpec", "CampaignResult", "run_campaign", "load"]
_WHERE = {"CampaignSpec": "spec", "CampaignResult": "run", "run_campaign": "run", "load": "store"}


def __getattr__(name: str):
    """The API on first use (PEP 562): ``marsis --help`` and ``marsis launch`` import this
    package's CLI, which must not load numpy and the campaign's stack."""
    if name in _WHERE:
        import importlib
        return getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
