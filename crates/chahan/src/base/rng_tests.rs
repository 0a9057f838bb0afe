//! The hash against references outside this crate: `mix64` is SplitMix64's finaliser (Steele,
//! Lea & Flood 2014; Vigna's `splitmix64.c`), and `uniform` is the documented composition of
//! it, pinned by recorded values so that a change of the bits (which would change every
//! recording's replay on every target) cannot pass unnoticed.

use super::*;

/// SplitMix64's state advances by the golden gamma `0x9e3779b97f4a7c15`, and each output is
/// the finaliser of the state: the published outputs for seed 1234567 (the reference
/// implementation's test vector) and the first output for seed 0.
#[test]
fn mix64_is_splitmix64s_finaliser_with_its_published_outputs() {
    let gamma = 0x9e37_79b9_7f4a_7c15u64;
    let mut state = 1_234_567u64;
    for expected in [
        6_457_827_717_110_365_317u64,
        3_203_168_211_198_807_973,
        9_817_491_932_198_370_423,
        4_593_380_528_125_082_431,
        16_408_922_859_458_223_821,
    ] {
        state = state.wrapping_add(gamma);
        assert_eq!(mix64(state), expected);
    }
    assert_eq!(mix64(gamma), 0xe220_a839_7b1d_cdaf);
}

/// `uniform(seed, stream, index)` keeps the top 53 bits of
/// `mix64(seed ^ mix64(stream · gamma ^ mix64(index)))` as a fraction of 2⁵³ (recorded values:
/// a recording replays to the same bits only while these hold).
#[test]
fn uniform_is_the_top_53_bits_of_the_documented_hash() {
    for (seed, stream, index, bits) in [
        (1u64, 0u64, 5u64, 0x3fea_fe27_0942_819cu64),
        (1, 1, 5, 0x3fef_18df_bd3a_93f0),
        (2, 0, 5, 0x3fb1_0bf1_55a8_cf68),
        (7, 3, 0, 0x3fe9_6acf_cff2_41d6),
    ] {
        assert_eq!(
            uniform(seed, stream, index).to_bits(),
            bits,
            "{seed} {stream} {index}"
        );
    }
}
