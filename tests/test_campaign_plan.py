"""A campaign's batches: every case once, in order, at most batch_cases each, and as much work
for every worker."""
import pytest

from marsis_sim.campaign.run import plan_batches


@pytest.mark.parametrize("cases, batch, workers", [(1109, 64, 2), (12, 4, 2), (120, 4, 1), (7, 64, 2),
                                                   (1, 16, 4), (96, 2, 1), (1000, 64, 3)])
def test_batches_hold_every_case_once_and_share_them_evenly(cases, batch, workers):
    todo = list(range(5, 5 + cases))
    bs = plan_batches(todo, batch, first_index=3, workers=workers)
    assert [c for b in bs for c in b.cases] == todo                 # every case once, in order
    assert [b.index for b in bs] == list(range(3, 3 + len(bs)))
    sizes = [len(b.cases) for b in bs]
    assert max(sizes) <= batch and max(sizes) - min(sizes) <= 1
    assert len(bs) == min(cases, -(-(-(-cases // batch)) // workers) * workers)
    if len(bs) % workers == 0:                                       # each worker the same number of batches,
        per = [sum(sizes[w::workers]) for w in range(workers)]       # so within one case per batch of each other
        assert max(per) - min(per) <= len(bs) // workers


def test_the_paper_campaign_on_two_workers_is_eighteen_batches_of_61_or_62():
    bs = plan_batches(list(range(1109)), 64, workers=2)
    assert len(bs) == 18 and sorted({len(b.cases) for b in bs}) == [61, 62]
    assert plan_batches([], 64, workers=2) == []
