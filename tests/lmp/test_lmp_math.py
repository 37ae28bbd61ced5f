"""LMP's loss terms against independent computations (float64 where it matters)."""

import pytest
import torch
from torch.distributions import Normal, kl_divergence
from torch.nn.utils.rnn import pack_padded_sequence

from lerobot_play.policies.common.goal_policy import masked_action_nll
from lerobot_play.policies.lmp.gaussian import DiagonalGaussian
from lerobot_play.policies.lmp.modeling_lmp import PlanRecognition, reverse_real_steps


def _windows(batch=5, steps=12, seed=0):
    g = torch.Generator().manual_seed(seed)
    lengths = torch.tensor([12, 3, 7, 1, 12])[:batch]
    is_pad = torch.arange(steps).unsqueeze(0) >= lengths.unsqueeze(1)
    return {
        "observation.state": torch.randn(batch, steps, 8, generator=g),
        "observation.environment_state": torch.randn(batch, steps, 11, generator=g),
        "action": torch.rand(batch, steps, 8, generator=g) * 2 - 1,
        "action_is_pad": is_pad,
    }, lengths


def test_kl_matches_torch_distributions_in_float64():
    g = torch.Generator().manual_seed(1)
    q = DiagonalGaussian(
        torch.randn(6, 5, generator=g, dtype=torch.float64),
        torch.rand(6, 5, generator=g, dtype=torch.float64) + 0.1,
    )
    p = DiagonalGaussian(
        torch.randn(6, 5, generator=g, dtype=torch.float64),
        torch.rand(6, 5, generator=g, dtype=torch.float64) + 0.1,
    )
    reference = kl_divergence(Normal(q.mean, q.std), Normal(p.mean, p.std)).sum(-1)
    torch.testing.assert_close(q.kl_to(p), reference, rtol=1e-12, atol=1e-12)
    assert torch.allclose(q.kl_to(q), torch.zeros(6, dtype=torch.float64))
    assert (q.kl_to(p) > 0).all()


def test_reverse_real_steps_reverses_only_the_real_prefix():
    x = torch.arange(2 * 5, dtype=torch.float32).view(2, 5, 1)
    out = reverse_real_steps(x, torch.tensor([3, 5]))
    assert out[0, :, 0].tolist() == [2.0, 1.0, 0.0, 3.0, 4.0]
    assert out[1, :, 0].tolist() == [9.0, 8.0, 7.0, 6.0, 5.0]
    torch.testing.assert_close(reverse_real_steps(out, torch.tensor([3, 5])), x)


@pytest.mark.parametrize("rnn_type", ["lstm", "gru"])
def test_plan_recognition_equals_packed_bidirectional_rnn(tiny_policy, rnn_type):
    """Our padding-aware bidirectional RNN computes what a packed 2-layer bidirectional nn.LSTM/GRU does."""
    torch.manual_seed(0)
    # raw encoding: the reference RNN reads the 19-D state and the 8-D action
    policy = tiny_policy("lmp", rnn_type=rnn_type, posterior_num_layers=2, state_encoding="raw")
    recognition: PlanRecognition = policy.model.recognition
    cls = torch.nn.LSTM if rnn_type == "lstm" else torch.nn.GRU
    hidden = policy.config.posterior_hidden_size
    reference = cls(27, hidden, num_layers=2, batch_first=True, bidirectional=True)
    with torch.no_grad():
        for layer in range(2):
            for name in ("weight_ih", "weight_hh", "bias_ih", "bias_hh"):
                getattr(reference, f"{name}_l{layer}").copy_(
                    getattr(recognition.forward_rnns[layer], f"{name}_l0")
                )
                getattr(reference, f"{name}_l{layer}_reverse").copy_(
                    getattr(recognition.backward_rnns[layer], f"{name}_l0")
                )
    batch, lengths = _windows()
    x = torch.cat([batch["observation.state"], batch["observation.environment_state"], batch["action"]], -1)
    x[batch["action_is_pad"]] = 1e3  # padding must not leak into the summary
    _, final = reference(pack_padded_sequence(x, lengths, batch_first=True, enforce_sorted=False))
    h_n = final[0] if isinstance(final, tuple) else final
    expected = recognition.head(torch.cat([h_n[-2], h_n[-1]], dim=-1))
    got = recognition(x[..., :19], x[..., 19:], lengths)
    torch.testing.assert_close(got.mean, expected.mean, rtol=1e-4, atol=1e-5)
    torch.testing.assert_close(got.std, expected.std, rtol=1e-4, atol=1e-5)


def test_masked_nll_equals_a_loop_over_real_steps(tiny_policy):
    torch.manual_seed(0)
    policy = tiny_policy("gcbc")
    batch, lengths = _windows()
    loss, info = policy.forward(batch)
    per_window, _ = policy.forward(batch, reduction="none")
    steps, total, means = 0, 0.0, []
    for b, n in enumerate(lengths.tolist()):  # independent: run each window alone, only its real steps
        one = {k: v[b : b + 1, :n] for k, v in batch.items() if k != "action_is_pad"}
        dist = policy.decoder(policy._training_windows(one).states, policy._training_windows(one).goal)
        nll = -dist.log_prob(one["action"]).sum()
        total, steps = total + nll.item(), steps + n
        means.append(nll.item() / n)
    assert loss.item() == pytest.approx(total / steps, rel=1e-5)
    torch.testing.assert_close(per_window, torch.tensor(means), rtol=1e-5, atol=1e-5)
    assert info["nll"] == pytest.approx(loss.item())


def test_lmp_loss_is_nll_plus_beta_kl(tiny_policy):
    torch.manual_seed(0)
    policy = tiny_policy("lmp", kl_beta=0.3)
    batch, lengths = _windows()
    torch.manual_seed(7)
    loss, info = policy.forward(batch)
    torch.manual_seed(7)  # the same posterior draw, recomputed stage by stage
    windows = policy._training_windows(batch)
    posterior = policy.model.recognition(windows.states, windows.actions, lengths)
    prior = policy.model.proposal(windows.states[:, 0], windows.goal)
    z = posterior.rsample()
    nll, _ = masked_action_nll(
        policy.model.decoder(windows.states, windows.goal, z), windows.actions, windows.is_pad
    )
    kl = kl_divergence(
        Normal(posterior.mean.double(), posterior.std.double()),
        Normal(prior.mean.double(), prior.std.double()),
    )
    expected = nll.item() + 0.3 * kl.sum(-1).mean().item()
    assert loss.item() == pytest.approx(expected, rel=1e-5)
    assert info["kl"] == pytest.approx(kl.sum(-1).mean().item(), rel=1e-5)
    assert info["kl_beta"] == 0.3


def test_kl_warmup_ramps_through_update_and_survives_save(tiny_policy, tmp_path):
    policy = tiny_policy("lmp", kl_beta=0.01, kl_warmup_steps=4)
    assert policy.kl_weight == 0.0
    for _ in range(2):
        policy.update()
    assert policy.kl_weight == pytest.approx(0.005)
    policy.save_pretrained(tmp_path)
    reloaded = type(policy).from_pretrained(tmp_path)
    assert reloaded.kl_weight == pytest.approx(0.005)
    for _ in range(10):
        reloaded.update()
    assert reloaded.kl_weight == pytest.approx(0.01)
