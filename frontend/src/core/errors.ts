/** The error of an edit that cannot be carried out: its message names the element or bond at
 * fault and says what to do. */
export class CommandError extends Error {}
