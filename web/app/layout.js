// The page's narrow-screen layout (app.css, "Narrow screens"): the header's menu button
// shows and hides the actions (a choice closes it, as does a tap elsewhere or Escape), and
// main's --sheet-height follows the panel's height where the panel is a bottom sheet, so
// the view, the statistics and the drop hint end above it.
export function initLayout({ header, menuButton, actions, main, sheet }) {
  const setOpen = (open) => {
    header.classList.toggle('menu-open', open);
    menuButton.setAttribute('aria-expanded', String(open));
  };
  menuButton.addEventListener('click', () => setOpen(!header.classList.contains('menu-open')));
  // the file input's label opens the picker: close once the choice is made, not before
  actions.addEventListener('click', (e) => { if (e.target.closest('button')) setOpen(false); });
  actions.addEventListener('change', () => setOpen(false));
  document.addEventListener('pointerdown', (e) => { if (!header.contains(e.target)) setOpen(false); });
  document.addEventListener('keydown', (e) => { if (e.key === 'Escape') setOpen(false); });

  const isSheet = () => getComputedStyle(main).getPropertyValue('--sheet').trim() === '1'; // app.css says
  const update = () => {
    main.style.setProperty('--sheet-height', isSheet() ? `${Math.ceil(sheet.getBoundingClientRect().height)}px` : '0px');
  };
  new ResizeObserver(update).observe(sheet);
  addEventListener('resize', update);
  update();
}
