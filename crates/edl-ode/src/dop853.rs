//! Dormand–Prince 8(5,3) with 7th-order dense output, exactly as in Hairer's DOP853.
//!
//! Method: P. J. Prince, J. R. Dormand, "High order embedded Runge-Kutta formulae", J. Comp.
//! Appl. Math. 7 (1981) 67-75, in the form of E. Hairer's Fortran DOP853 (version of 2004,
//! Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., section II.10); the coefficients below
//! are those of DP86CO.
//!
//! - 12 stages, the 8th-order solution `y1 = y + h Σ b_j k_j`, plus `f(t + h, y1)` after an
//!   accepted step (the next step's `k1`): 11 + 1 evaluations per accepted step, 11 per rejected;
//! - error: the 5th-order estimate `err5 = Σ ((Σ er_j k_j)/sk)²` and the 3rd-order estimate
//!   `err3 = Σ ((Σ b_j k_j − bhh1 k1 − bhh2 k9 − bhh3 k12)/sk)²`, combined as
//!   `err = |h| · err5 / sqrt(N (err5 + 0.01 err3))`, `sk = atol + rtol · max(|y0|, |y1|)`;
//! - step control as in DOPRI5 with `err^(1/8)`, β = 0, fac1 = 0.333, fac2 = 6, safe = 0.9
//!   (`err^(−1/8)` is evaluated as `|h · err5|^(−1/8) · (N · deno)^(1/16)`, `deno = err5 +
//!   0.01 err3`, by two table-driven powers, `power`, to a few ulp, side by side, and
//!   multiplied instead of divided; `h · safe` is folded into the first power's scale and the
//!   clamp is a predicted branch: shorter latency per step, see `common`);
//! - deliberate differences in the order of operations, all for the latency of a step: the
//!   8th-order sum is formed without the last stage and `y1 = (y + h Σ_{j<12} b_j k_j) +
//!   k12 · (b12 h)`, the 3rd-order estimate adds `(b12 − bhh3) k12` last, and the squares of
//!   both estimates are summed pairwise. They change the solution and the error norm by a few
//!   ulp; the counts of Hairer's runs are reproduced (tests/dop853.rs, Stats snapshots);
//! - initial step by HINIT with `iord = 8`;
//! - continuous extension CONTD8 of order 7 from three more stages (c = 0.1, 0.2, 7/9). They
//!   are computed **lazily**: only for steps whose dense output is used (the observer calls
//!   [`DenseStep::interpolate`], or an event is located in the step). Hairer's DOP853 computes
//!   them for every step when dense output is requested (IOUT = 2), so with an observer that
//!   interpolates in every step the counts equal Hairer's `NFCN`; otherwise they are lower.
//!
//! Counting: `rhs_evaluations = 1 + 1 (HINIT) + 11 per attempted step + 1 per accepted step
//! + 3 per step whose dense output is used`. Hairer's `NFCN` starts at 2 even when the initial
//! step is given; his `NREJCT` skips rejections before the first accepted step.
//!
//! Shared with the other methods (`skeleton`): the set-up, the event handling and observer
//! call of each accepted step (including the count of the lazy dense stages), the result;
//! shared with DOPRI5 (`skeleton::RkSteps`): the budget checks, the stretched last step and the
//! bookkeeping around the new step size. Its own: the twelve stages (no FSAL: `f(t + h, y1)`
//! is evaluated after the accept test), the combined 5th/3rd-order error norm and the
//! `err^(1/8)` factor.

// The coefficients are written with all the digits Hairer publishes (30); the compiler rounds
// them correctly to f64.
#![allow(clippy::excessive_precision)]

use core::cell::{Cell, OnceCell};

use nalgebra::SVector;

use crate::common::{clamped_step, find_non_finite, max_by_compare, sum_of_squares};
use crate::dense::{DenseStep, Interpolant};
use crate::event::EventSet;
use crate::options::{OdeSystem, Options, first_non_finite};
use crate::power::dop853_powers;
use crate::skeleton::{RkSteps, adaptive_setup, empty_solution};
use crate::stats::Solution;
use crate::{OdeError, Solver};

const C2: f64 = 0.526_001_519_587_677_318_785_587_544_488e-1;
const C3: f64 = 0.789_002_279_381_515_978_178_381_316_732e-1;
const C4: f64 = 0.118_350_341_907_227_396_726_757_197_510;
const C5: f64 = 0.281_649_658_092_772_603_273_242_802_490;
const C6: f64 = 0.333_333_333_333_333_333_333_333_333_333;
const C7: f64 = 0.25;
const C8: f64 = 0.307_692_307_692_307_692_307_692_307_692;
const C9: f64 = 0.651_282_051_282_051_282_051_282_051_282;
const C10: f64 = 0.6;
const C11: f64 = 0.857_142_857_142_857_142_857_142_857_142;
const C14: f64 = 0.1;
const C15: f64 = 0.2;
const C16: f64 = 0.777_777_777_777_777_777_777_777_777_778;

const B1: f64 = 5.429_373_411_656_876_223_805_357_663_63e-2;
const B6: f64 = 4.450_312_892_752_408_881_441_139_505_66;
const B7: f64 = 1.891_517_899_314_500_383_042_815_990_44;
const B8: f64 = -5.801_203_960_010_584_781_467_211_422_7;
const B9: f64 = 3.111_643_669_578_198_944_089_160_623_7e-1;
const B10: f64 = -1.521_609_496_625_160_785_561_788_068_05e-1;
const B11: f64 = 2.013_654_008_040_303_483_747_765_375_01e-1;
const B12: f64 = 4.471_061_572_777_259_051_768_855_690_43e-2;

const BHH1: f64 = 0.244_094_488_188_976_377_952_755_905_512;
const BHH2: f64 = 0.733_846_688_281_611_857_341_361_741_547;
const BHH3: f64 = 0.220_588_235_294_117_647_058_823_529_412e-1;

const ER1: f64 = 0.131_200_449_941_948_807_325_010_299_6e-1;
const ER6: f64 = -0.122_515_644_637_620_444_072_056_975_3e1;
const ER7: f64 = -0.495_758_949_657_250_191_521_407_995_2;
const ER8: f64 = 0.166_437_718_245_498_653_696_153_041_5e1;
const ER9: f64 = -0.350_328_848_749_973_681_688_648_729_0;
const ER10: f64 = 0.334_179_118_713_017_479_029_731_884_1;
const ER11: f64 = 0.819_232_064_851_157_124_657_074_261_3e-1;
const ER12: f64 = -0.223_553_078_638_862_952_588_442_784_5e-1;

const A21: f64 = 5.260_015_195_876_773_187_855_875_444_88e-2;
const A31: f64 = 1.972_505_698_453_789_945_445_953_291_83e-2;
const A32: f64 = 5.917_517_095_361_369_836_337_859_875_49e-2;
const A41: f64 = 2.958_758_547_680_684_918_168_929_937_75e-2;
const A43: f64 = 8.876_275_643_042_054_754_506_789_813_24e-2;
const A51: f64 = 2.413_651_341_592_666_855_023_697_986_65e-1;
const A53: f64 = -8.845_494_793_282_860_853_448_649_627_17e-1;
const A54: f64 = 9.248_340_032_617_920_031_157_379_665_43e-1;
const A61: f64 = 3.703_703_703_703_703_703_703_703_703_7e-2;
const A64: f64 = 1.708_286_087_294_738_712_796_044_821_73e-1;
const A65: f64 = 1.254_676_875_668_224_250_166_918_141_23e-1;
const A71: f64 = 3.710_937_5e-2;
const A74: f64 = 1.702_522_110_195_440_393_149_780_602_72e-1;
const A75: f64 = 6.021_653_898_045_596_068_502_193_972_83e-2;
const A76: f64 = -1.757_812_5e-2;
const A81: f64 = 3.709_200_011_850_479_271_087_793_198_36e-2;
const A84: f64 = 1.703_839_257_122_399_938_102_140_547_05e-1;
const A85: f64 = 1.072_620_304_463_732_846_518_091_991_68e-1;
const A86: f64 = -1.531_943_774_862_440_175_279_361_582_36e-2;
const A87: f64 = 8.273_789_163_814_022_887_584_737_660_02e-3;
const A91: f64 = 6.241_109_587_160_757_171_144_295_778_12e-1;
const A94: f64 = -3.360_892_629_446_941_294_068_571_098_25;
const A95: f64 = -8.682_193_468_417_260_068_181_898_914_53e-1;
const A96: f64 = 2.759_209_969_944_670_830_494_156_007_97e1;
const A97: f64 = 2.015_406_755_047_789_340_861_867_889_79e1;
const A98: f64 = -4.348_988_418_106_995_884_773_662_551_44e1;
const A101: f64 = 4.776_625_364_382_643_658_904_339_085_27e-1;
const A104: f64 = -2.488_114_619_971_667_641_926_425_864_68;
const A105: f64 = -5.902_908_268_368_429_963_714_464_757_43e-1;
const A106: f64 = 2.123_005_144_818_119_423_472_889_498_97e1;
const A107: f64 = 1.527_923_363_288_242_358_325_969_229_38e1;
const A108: f64 = -3.328_821_096_898_486_291_944_532_655_87e1;
const A109: f64 = -2.033_120_170_850_862_613_582_229_285_93e-2;
const A111: f64 = -9.371_424_300_859_873_257_170_402_165_8e-1;
const A114: f64 = 5.186_372_428_844_063_708_300_238_532_09;
const A115: f64 = 1.091_437_348_996_729_578_185_002_546_54;
const A116: f64 = -8.149_787_010_746_926_125_139_972_673_57;
const A117: f64 = -1.852_006_565_999_695_986_415_661_807_01e1;
const A118: f64 = 2.273_948_709_935_050_428_189_700_567_34e1;
const A119: f64 = 2.493_605_552_679_652_389_870_893_967_62;
const A1110: f64 = -3.046_764_471_898_219_500_382_366_902_2;
const A121: f64 = 2.273_310_147_516_538_207_923_597_684_49;
const A124: f64 = -1.053_449_546_673_725_019_840_666_898_79e1;
const A125: f64 = -2.000_872_058_224_862_499_096_757_184_44;
const A126: f64 = -1.795_893_186_311_879_891_727_659_505_34e1;
const A127: f64 = 2.794_888_452_941_996_005_084_998_088_37e1;
const A128: f64 = -2.858_998_277_135_023_694_740_655_086_74;
const A129: f64 = -8.872_856_933_530_629_544_335_492_892_58;
const A1210: f64 = 1.236_056_717_579_430_306_472_662_015_28e1;
const A1211: f64 = 6.433_927_460_157_635_303_559_704_840_46e-1;
const A141: f64 = 5.616_750_228_304_795_233_929_092_196_81e-2;
const A147: f64 = 2.535_002_102_166_248_110_887_947_653_33e-1;
const A148: f64 = -2.462_390_374_708_024_899_174_414_754_41e-1;
const A149: f64 = -1.241_914_232_638_163_604_690_101_406_26e-1;
const A1410: f64 = 1.532_917_982_787_656_973_120_632_268_5e-1;
const A1411: f64 = 8.201_052_295_634_689_884_916_666_020_57e-3;
const A1412: f64 = 7.567_897_660_545_699_761_386_035_895_84e-3;
const A1413: f64 = -8.298e-3;
const A151: f64 = 3.183_464_816_350_214_050_607_684_732_61e-2;
const A156: f64 = 2.830_090_967_236_677_552_883_229_614_02e-2;
const A157: f64 = 5.354_198_830_743_856_762_237_973_843_72e-2;
const A158: f64 = -5.492_374_857_139_098_846_465_693_403_06e-2;
const A1511: f64 = -1.083_473_286_972_493_228_585_093_169_94e-4;
const A1512: f64 = 3.825_710_908_356_584_129_549_201_923_23e-4;
const A1513: f64 = -3.404_650_086_874_045_608_029_771_144_92e-4;
const A1514: f64 = 1.413_124_436_746_325_002_780_746_183_66e-1;
const A161: f64 = -4.288_963_015_837_919_234_085_735_386_92e-1;
const A166: f64 = -4.697_621_415_361_163_843_144_494_472_06;
const A167: f64 = 7.683_421_196_062_599_041_842_409_538_78;
const A168: f64 = 4.068_989_818_397_110_079_702_135_543_31;
const A169: f64 = 3.567_271_874_552_811_092_706_695_430_21e-1;
const A1613: f64 = -1.399_024_165_159_014_621_294_180_097_34e-3;
const A1614: f64 = 2.947_514_789_152_772_338_955_627_214_9;
const A1615: f64 = -9.150_958_472_179_870_010_818_701_871_38;

/// Rows of the dense-output coefficients d_{4..7, j} for the stages
/// (1, 6, 7, 8, 9, 10, 11, 12, f(t+h), 14, 15, 16).
const D: [[f64; 12]; 4] = [
    [
        -0.842_893_827_610_901_286_513_534_911_42e1,
        0.566_714_953_519_377_769_625_317_835_90,
        -0.306_894_994_594_989_169_127_973_047_27e1,
        0.238_466_765_651_206_982_877_281_496_80e1,
        0.211_703_458_244_502_827_671_551_499_46e1,
        -0.871_391_583_777_972_992_067_899_074_90,
        0.224_043_743_026_078_827_585_417_716_50e1,
        0.631_578_778_769_468_818_155_702_492_90,
        -0.889_903_364_513_333_108_206_981_174_00e-1,
        0.181_485_055_208_547_272_566_564_049_62e2,
        -0.919_463_239_247_835_540_004_519_844_36e1,
        -0.443_603_638_759_489_396_643_105_720_00e1,
    ],
    [
        0.104_275_086_425_791_346_034_131_510_09e2,
        0.242_283_491_775_258_182_884_301_753_19e3,
        0.165_200_451_717_270_281_985_053_948_87e3,
        -0.374_546_754_722_690_202_795_183_121_52e3,
        -0.221_136_668_531_253_060_362_709_385_78e2,
        0.773_343_266_847_226_383_896_038_988_08e1,
        -0.306_740_847_310_893_981_820_612_136_26e2,
        -0.933_213_052_643_022_787_295_672_217_06e1,
        0.156_972_381_217_708_438_861_310_910_75e2,
        -0.311_394_032_195_651_776_772_828_504_11e2,
        -0.935_292_435_884_447_838_657_138_626_64e1,
        0.358_168_414_863_940_837_524_658_985_40e2,
    ],
    [
        0.199_850_532_420_024_338_209_876_536_17e2,
        -0.387_037_308_749_351_765_551_059_017_42e3,
        -0.189_178_138_195_167_568_828_308_383_28e3,
        0.527_808_159_205_423_649_005_610_166_86e3,
        -0.115_739_025_399_596_301_261_418_711_34e2,
        0.688_123_269_469_630_001_696_669_226_61e1,
        -0.100_060_509_669_108_384_031_838_609_80e1,
        0.777_713_779_805_344_320_928_692_657_40,
        -0.277_820_575_235_350_840_659_320_043_39e1,
        -0.601_966_952_312_641_207_582_673_808_46e2,
        0.843_204_055_066_771_610_181_599_037_84e2,
        0.119_922_911_361_827_893_280_351_300_30e2,
    ],
    [
        -0.256_939_334_627_037_490_033_125_861_29e2,
        -0.154_189_748_690_236_433_740_539_936_27e3,
        -0.231_529_379_176_045_495_675_360_391_09e3,
        0.357_639_117_910_614_123_782_853_499_10e3,
        0.934_053_241_836_243_100_039_076_917_04e2,
        -0.374_583_231_364_516_331_568_751_393_51e2,
        0.104_099_649_508_962_300_451_472_461_84e3,
        0.298_402_934_266_605_031_233_443_635_79e2,
        -0.435_334_565_900_111_437_544_321_750_58e2,
        0.963_245_539_591_882_829_483_949_506_00e2,
        -0.391_772_616_756_154_391_652_314_861_72e2,
        -0.149_726_836_257_985_625_814_221_252_76e3,
    ],
];

const FAC1: f64 = 0.333;
const FAC2: f64 = 6.0;
const SAFE: f64 = 0.9;

/// The stages of one accepted step, from which the 7th-order continuous extension is built on
/// first use (three more RHS evaluations, through `rhs`, counted in `evaluations`).
pub(crate) struct Dop853Dense<'a, const N: usize> {
    pub(crate) t: f64,
    pub(crate) h: f64,
    pub(crate) y: &'a SVector<f64, N>,
    pub(crate) y1: &'a SVector<f64, N>,
    /// k1, k6, k7, k8, k9, k10, k11, k12, f(t + h, y1).
    pub(crate) k: [&'a SVector<f64, N>; 9],
    pub(crate) rhs: &'a dyn Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
    pub(crate) cont: OnceCell<[SVector<f64, N>; 8]>,
    pub(crate) evaluations: Cell<u64>,
}

impl<const N: usize> core::fmt::Debug for Dop853Dense<'_, N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Dop853Dense")
            .field("t", &self.t)
            .field("h", &self.h)
            .field("built", &self.cont.get().is_some())
            .finish()
    }
}

impl<const N: usize> Dop853Dense<'_, N> {
    /// The coefficients r1..r8 of CONTD8.
    pub(crate) fn coefficients(&self) -> &[SVector<f64, N>; 8] {
        self.cont.get_or_init(|| {
            let (t, h, y) = (self.t, self.h, self.y);
            let [k1, k6, k7, k8, k9, k10, k11, k12, kn] = self.k;
            let y14 = y
                + (k1 * A141
                    + k7 * A147
                    + k8 * A148
                    + k9 * A149
                    + k10 * A1410
                    + k11 * A1411
                    + k12 * A1412
                    + kn * A1413)
                    * h;
            let k14 = (self.rhs)(t + C14 * h, &y14);
            let y15 = y
                + (k1 * A151
                    + k6 * A156
                    + k7 * A157
                    + k8 * A158
                    + k11 * A1511
                    + k12 * A1512
                    + kn * A1513
                    + k14 * A1514)
                    * h;
            let k15 = (self.rhs)(t + C15 * h, &y15);
            let y16 = y
                + (k1 * A161
                    + k6 * A166
                    + k7 * A167
                    + k8 * A168
                    + k9 * A169
                    + kn * A1613
                    + k14 * A1614
                    + k15 * A1615)
                    * h;
            let k16 = (self.rhs)(t + C16 * h, &y16);
            self.evaluations.set(self.evaluations.get() + 3);
            let ydiff = self.y1 - y;
            let bspl = k1 * h - ydiff;
            let mut r = [SVector::<f64, N>::zeros(); 8];
            r[0] = *y;
            r[1] = ydiff;
            r[2] = bspl;
            r[3] = ydiff - kn * h - bspl;
            let ks = [k1, k6, k7, k8, k9, k10, k11, k12, kn, &k14, &k15, &k16];
            for (row, d) in D.iter().enumerate() {
                let mut acc = SVector::<f64, N>::zeros();
                for (kj, dj) in ks.iter().zip(d.iter()) {
                    acc += *kj * *dj;
                }
                r[4 + row] = acc * h;
            }
            r
        })
    }
}

/// Hairer's DOP853: explicit Runge–Kutta 8(5,3) of Dormand & Prince with 7th-order dense output.
/// See the module docs of the source for the exact algorithm and counting conventions.
///
/// `y' = y cos t` from `y(0) = 1` has the closed form `y = e^(sin t)`; at `rtol = atol =
/// 1e-12` DOP853 meets it at `t = 20` within 1e-10, and its 7th-order dense output at the
/// middle of every step within 1e-10:
///
/// ```
/// use edl_ode::{Dop853, NoEvents, Options, Solver};
/// use nalgebra::Vector1;
///
/// let f = |t: f64, y: &Vector1<f64>| y * t.cos();
/// let mut worst: f64 = 0.0;
/// let sol = Dop853::new(Options::new(1e-12, 1e-12))
///     .integrate(&f, 0.0, Vector1::new(1.0), 20.0, &NoEvents, |step| {
///         let t = 0.5 * (step.t_start() + step.t_end());
///         worst = worst.max((step.interpolate(t)[0] - t.sin().exp()).abs());
///     })
///     .unwrap();
/// assert!((sol.y[0] - 20.0_f64.sin().exp()).abs() < 1e-10);
/// assert!(worst < 1e-10, "{worst}");
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Dop853<const N: usize> {
    options: Options<N>,
}

impl<const N: usize> Dop853<N> {
    /// A solver with the given options (validated when `integrate` is called).
    pub fn new(options: Options<N>) -> Self {
        Self { options }
    }

    /// The options.
    pub fn options(&self) -> &Options<N> {
        &self.options
    }
}

impl<const N: usize> Solver<N> for Dop853<N> {
    fn integrate<S: OdeSystem<N>, E: EventSet<N>, O: FnMut(&DenseStep<'_, N>)>(
        &mut self,
        system: &S,
        t0: f64,
        y0: SVector<f64, N>,
        t_end: f64,
        events: &E,
        observer: O,
    ) -> Result<Solution<N>, OdeError> {
        let opt = &self.options;
        let Some((posneg, hmax)) = adaptive_setup(opt, t0, &y0, t_end)? else {
            return Ok(empty_solution(t0, y0));
        };
        let tol = &opt.tolerances;
        // Step-size control, written for latency (see `common`): with β = 0 and expo1 = 1/8,
        // Hairer's h / max(1/fac2, min(1/fac1, err^(1/8) / safe)) is identically
        // h · clamp(safe · err^(−1/8), fac1, fac2) (after a rejection h · max(fac1, ...)), and
        // err^(−1/8) = |h · err5|^(−1/8) · (N · deno)^(1/16), with err5 and deno the sums of
        // squares of the two error estimates (Hairer's ERR and DENO), by two table-driven
        // powers (`power`, about 30 cycles each, side by side) instead of a square root, a
        // division and `powf` (about 120 cycles). Equal to Hairer's arithmetic to a few ulp; the
        // counts of Hairer's runs are reproduced (tests/dop853.rs, Stats snapshots).
        let (power_err, power_deno) = dop853_powers();
        let rhs = |t: f64, y: &SVector<f64, N>| system.rhs(t, y);

        let (mut run, mut k1, mut steps) = RkSteps::start(
            system, opt, events, observer, t0, &y0, t_end, posneg, hmax, 8,
        )?;
        let mut t = t0;
        let mut y = y0;

        loop {
            let h = steps.begin(opt, t)?;

            // Each stage adds the newest derivative last, so that only one multiply-add waits
            // for the previous RHS (shorter dependency chain; the same sums to rounding).
            let k2 = system.rhs(t + C2 * h, &(y + k1 * (h * A21)));
            let k3 = system.rhs(t + C3 * h, &((y + k1 * (h * A31)) + k2 * (h * A32)));
            let k4 = system.rhs(t + C4 * h, &((y + k1 * (h * A41)) + k3 * (h * A43)));
            let k5 = system.rhs(
                t + C5 * h,
                &((y + (k1 * A51 + k3 * A53) * h) + k4 * (h * A54)),
            );
            let k6 = system.rhs(
                t + C6 * h,
                &((y + (k1 * A61 + k4 * A64) * h) + k5 * (h * A65)),
            );
            let k7 = system.rhs(
                t + C7 * h,
                &((y + (k1 * A71 + k4 * A74 + k5 * A75) * h) + k6 * (h * A76)),
            );
            let k8 = system.rhs(
                t + C8 * h,
                &((y + (k1 * A81 + k4 * A84 + k5 * A85 + k6 * A86) * h) + k7 * (h * A87)),
            );
            let k9 = system.rhs(
                t + C9 * h,
                &((y + (k1 * A91 + k4 * A94 + k5 * A95 + k6 * A96 + k7 * A97) * h)
                    + k8 * (h * A98)),
            );
            let k10 = system.rhs(
                t + C10 * h,
                &((y + (k1 * A101 + k4 * A104 + k5 * A105 + k6 * A106 + k7 * A107 + k8 * A108)
                    * h)
                    + k9 * (h * A109)),
            );
            let k11 = system.rhs(
                t + C11 * h,
                &((y + (k1 * A111
                    + k4 * A114
                    + k5 * A115
                    + k6 * A116
                    + k7 * A117
                    + k8 * A118
                    + k9 * A119)
                    * h)
                    + k10 * (h * A1110)),
            );
            let tph = t + h;
            let k12 = system.rhs(
                tph,
                &((y + (k1 * A121
                    + k4 * A124
                    + k5 * A125
                    + k6 * A126
                    + k7 * A127
                    + k8 * A128
                    + k9 * A129
                    + k10 * A1210)
                    * h)
                    + k11 * (h * A1211)),
            );
            run.stats.rhs_evaluations += 11;
            // The 8th-order solution; its sum without the last stage is ready before k12, so
            // that y1 and the 3rd-order estimate wait for one product and one sum only.
            let bsum_early =
                k1 * B1 + k6 * B6 + k7 * B7 + k8 * B8 + k9 * B9 + k10 * B10 + k11 * B11;
            let y1 = (y + bsum_early * h) + k12 * (B12 * h);

            // Error estimates: Hairer's sums of the stages, divided by sk (which needs y1, hence
            // k12: on the critical path), squared and summed pairwise.
            let mut scaled5 = SVector::<f64, N>::zeros();
            let mut scaled3 = SVector::<f64, N>::zeros();
            for i in 0..N {
                let sk = tol.atol[i] + tol.rtol[i] * max_by_compare(y[i].abs(), y1[i].abs());
                let e3 = (bsum_early[i] - BHH1 * k1[i] - BHH2 * k9[i]) + (B12 - BHH3) * k12[i];
                scaled3[i] = e3 / sk;
                let e5 = ER1 * k1[i]
                    + ER6 * k6[i]
                    + ER7 * k7[i]
                    + ER8 * k8[i]
                    + ER9 * k9[i]
                    + ER10 * k10[i]
                    + ER11 * k11[i]
                    + ER12 * k12[i];
                scaled5[i] = e5 / sk;
            }
            let err = sum_of_squares(&scaled5);
            let err2 = sum_of_squares(&scaled3);
            let mut deno = err + 0.01 * err2;
            if deno <= 0.0 {
                deno = 1.0;
            }
            let n_deno = N as f64 * deno;
            // |h · err5|^(−1/8) · (N · deno)^(1/16) = err^(−1/8), without a division.
            let herr = (h * err).abs();
            let deno_pow = power_deno.scaled(n_deno, 1.0);
            // Hairer's err, for the accept test (a branch, off the critical path).
            let err = herr * (1.0 / n_deno).sqrt();
            if !err.is_finite() {
                let component = find_non_finite(&[
                    &y1, &k12, &k11, &k10, &k9, &k8, &k7, &k6, &k5, &k4, &k3, &k2,
                ]);
                return Err(OdeError::NonFinite { t, h, component });
            }
            if err <= 1.0 {
                // h · safe · err^(−1/8), clamped.
                let h_new =
                    clamped_step(h, power_err.scaled(herr, SAFE * h) * deno_pow, FAC1, FAC2);
                let kn = system.rhs(tph, &y1);
                run.stats.rhs_evaluations += 1;
                if let Some(component) = first_non_finite(&kn) {
                    return Err(OdeError::NonFinite { t, h, component });
                }
                let t_new = steps.step_end(tph);
                let dense = Dop853Dense {
                    t,
                    h,
                    y: &y,
                    y1: &y1,
                    k: [&k1, &k6, &k7, &k8, &k9, &k10, &k11, &k12, &kn],
                    rhs: &rhs,
                    cont: OnceCell::new(),
                    evaluations: Cell::new(0),
                };
                let step = DenseStep {
                    t_start: t,
                    t_end: t_new,
                    y_start: y,
                    y_end: y1,
                    interp: Interpolant::Dop853(&dense),
                };
                if let Some(solution) = run.accept(&step, h)? {
                    return Ok(solution);
                }
                k1 = kn;
                y = y1;
                t = t_new;
                if steps.last() {
                    return Ok(run.reached_end(t, y));
                }
                steps.accepted(h_new);
            } else {
                let factor = power_err.scaled(herr, SAFE) * deno_pow;
                steps.rejected(factor, FAC1, &mut run.stats);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The transcribed tableau satisfies the row-sum conditions Σ_j a_ij = c_i and the order
    /// conditions Σ b_j = 1, Σ b_j c_j = 1/2, ..., Σ b_j c_j^7 = 1/8.
    #[test]
    fn tableau_consistency() {
        let rows: [(f64, &[f64]); 14] = [
            (C2, &[A21]),
            (C3, &[A31, A32]),
            (C4, &[A41, A43]),
            (C5, &[A51, A53, A54]),
            (C6, &[A61, A64, A65]),
            (C7, &[A71, A74, A75, A76]),
            (C8, &[A81, A84, A85, A86, A87]),
            (C9, &[A91, A94, A95, A96, A97, A98]),
            (C10, &[A101, A104, A105, A106, A107, A108, A109]),
            (C11, &[A111, A114, A115, A116, A117, A118, A119, A1110]),
            (
                1.0,
                &[A121, A124, A125, A126, A127, A128, A129, A1210, A1211],
            ),
            (C14, &[A141, A147, A148, A149, A1410, A1411, A1412, A1413]),
            (C15, &[A151, A156, A157, A158, A1511, A1512, A1513, A1514]),
            (C16, &[A161, A166, A167, A168, A169, A1613, A1614, A1615]),
        ];
        for (i, (c, a)) in rows.iter().enumerate() {
            let s: f64 = a.iter().sum();
            assert!((s - c).abs() < 1e-14, "row {i}: {s} vs {c}");
        }
        let b = [B1, B6, B7, B8, B9, B10, B11, B12];
        let c = [0.0, C6, C7, C8, C9, C10, C11, 1.0];
        for q in 0..8 {
            let s: f64 = b.iter().zip(c.iter()).map(|(b, c)| b * c.powi(q)).sum();
            let exact = 1.0 / f64::from(q + 1);
            assert!((s - exact).abs() < 1e-13, "q = {q}: {s} vs {exact}");
        }
        // The 5th-order error estimate has zero weight sum (it estimates a difference).
        let er: f64 = [ER1, ER6, ER7, ER8, ER9, ER10, ER11, ER12].iter().sum();
        assert!(er.abs() < 1e-14, "{er}");
        // The 3rd-order embedded weights sum to one.
        assert!((BHH1 + BHH2 + BHH3 - 1.0).abs() < 1e-14);
    }
}
