import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from nudge_dsl.runtime.networks import OptionMLPs


def _bank(options: int, parts: int, seed: int) -> OptionMLPs:
    torch.manual_seed(seed)
    return OptionMLPs(parts * options, 5, (7, 6), 4)


def _reference(bank: OptionMLPs, x, group, nets: slice, parts: int) -> torch.Tensor:
    """The full forward, then each row's own nets picked out of it."""
    out = bank(x, nets)  # (B, parts·G, outputs)
    groups = out.shape[1] // parts
    columns = torch.stack([p * groups + group for p in range(parts)], dim=1)
    return out.gather(1, columns[..., None].expand(-1, -1, out.shape[2]))


@settings(max_examples=40, deadline=None)
@given(
    options=st.integers(1, 4),
    parts=st.integers(1, 3),
    groups=st.lists(st.integers(0, 3), max_size=30),
    seed=st.integers(0, 2**16),
)
def test_own_nets_equal_the_full_forward_picked_per_row(options, parts, groups, seed):
    bank = _bank(options, parts, seed)
    group = torch.tensor([g % options for g in groups], dtype=torch.long)
    x = torch.randn(len(group), 5)
    nets = slice(0, parts * options)
    own = bank.own(x, group, nets, parts)
    expected = _reference(bank, x, group, nets, parts)
    assert own.shape == (len(group), parts, 4)
    torch.testing.assert_close(own, expected)
    if len(group):  # the same gradients reach every weight, including unused groups' zeros
        weights = torch.randn_like(own)
        mine = torch.autograd.grad((own * weights).sum(), list(bank.parameters()))
        theirs = torch.autograd.grad((expected * weights).sum(), list(bank.parameters()))
        for a, b in zip(mine, theirs, strict=True):
            torch.testing.assert_close(a, b)


def test_own_nets_read_only_their_slice_of_the_bank():
    bank = _bank(options=3, parts=3, seed=0)
    group = torch.tensor([2, 0, 2, 1])
    x = torch.randn(4, 5)
    terminators = slice(6, 9)  # the third part of each option, on its own
    own = bank.own(x, group, terminators, parts=1)
    full = bank(x)
    torch.testing.assert_close(own[:, 0], full[torch.arange(4), 6 + group])
