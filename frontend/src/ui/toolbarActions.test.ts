import { describe, expect, it } from "vitest";
import { buttonsThatFit } from "./ToolbarActions";

describe("the toolbar's buttons that fit", () => {
  it("shows all when they fit, else as many as leave room for More", () => {
    expect(buttonsThatFit([50, 50, 50], 200, 6, 80)).toBe(3); // 168 px
    expect(buttonsThatFit([50, 50, 50], 160, 6, 80)).toBe(1); // More (80) + 56 fits, + 112 does not
    expect(buttonsThatFit([50, 50, 50], 60, 6, 80)).toBe(0); // only More
    expect(buttonsThatFit([], 0)).toBe(0);
  });
});
