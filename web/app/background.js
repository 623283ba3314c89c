// The colour every pane clears to (sRGB bytes, drawn unconverted): what the image
// comparisons (the difference pane, the tests) count as no surface.
export const BACKGROUND = [24, 26, 31];
